//! fixel side by side with `euc` and the host tests' f32 rasterizer on the
//! reference scene.
