//! Fill-rule tests against ASCII pictures.
