# Sourced by the firmware scripts: `thumb_cargo ARGS...` runs cargo for a
# thumb target into "$thumb_target" (the caller sets it). With rustup's
# thumb targets set THUMB_CARGO=cargo; by default it uses Debian's rustc,
# which builds `core` from its library source with -Zbuild-std and links
# with arm-none-eabi-ld (EMBEDDED.md).
thumb_cargo() {
  if [ -n "${THUMB_CARGO:-}" ]; then
    "$THUMB_CARGO" "$@" --target-dir "$thumb_target"
    return
  fi
  RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 \
    CARGO_TARGET_THUMBV6M_NONE_EABI_LINKER=arm-none-eabi-ld \
    CARGO_TARGET_THUMBV7M_NONE_EABI_LINKER=arm-none-eabi-ld \
    CARGO_TARGET_THUMBV7EM_NONE_EABIHF_LINKER=arm-none-eabi-ld \
    /usr/bin/cargo "$@" -Zbuild-std=core --target-dir "$thumb_target"
}
