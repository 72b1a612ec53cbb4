//! Strip (band) rendering: a target holding a few rows of a taller frame.
