//! Conversion of the frame's colors to display formats.
