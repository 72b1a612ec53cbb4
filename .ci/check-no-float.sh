#!/usr/bin/env bash
# Fails if any given ARM object, archive (.rlib, .a) or ELF uses floating point:
# a soft-float helper among its symbols (defined or undefined), or, in code it
# contains, an instruction of the FPU (VFP / MVE mnemonics all begin with "v").
#
#   .ci/check-no-float.sh FILE...     check the files
#   .ci/check-no-float.sh --self-test check that the check catches float use
#
# Integer helpers stay allowed: 64-bit multiply, shifts and division
# (__aeabi_lmul, __aeabi_llsl, __aeabi_ldivmod, __aeabi_uidivmod, __divmoddi4,
# ...), memory helpers (__aeabi_memcpy, ...).
set -euo pipefail

# The ARM run-time ABI's float helpers: __aeabi_f* and __aeabi_d* (add, sub,
# mul, div, compare, conversions from float and double), conversions to float
# and double from integers (__aeabi_i2f, __aeabi_ul2d, ...) and half precision.
# libgcc / compiler-builtins names for s(ingle), d(ouble), t(f128), h(alf), x:
# arithmetic, comparisons, conversions, powi and complex products. libm names,
# which compiler-builtins also provides.
SOFT_FLOAT='__aeabi_[fd][a-z0-9]+|__aeabi_u?[il]2[fdh]|__aeabi_h2f(_alt)?'
SOFT_FLOAT+='|__(add|sub|mul|div)[sdthx]f3|__neg[sdthx]f2'
SOFT_FLOAT+='|__(eq|ne|ge|gt|le|lt|unord|cmp)[sdthx]f2'
SOFT_FLOAT+='|__(extend|trunc)[sdthx]f[sdthx]f2'
SOFT_FLOAT+='|__fix(uns)?[sdthx]f[sdt]i|__float(un)?[sdt]i[sdthx]f'
SOFT_FLOAT+='|__powi[sdthx]f2|__(mul|div)[sdthx]c3'
SOFT_FLOAT+='|(sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|exp|exp2|expm1|log|log2|log10|log1p'
SOFT_FLOAT+='|pow|sqrt|cbrt|hypot|floor|ceil|round|roundeven|trunc|rint|fmod|fmin|fmax|fma|fabs|fdim'
SOFT_FLOAT+='|ldexp|frexp|modf|copysign|remainder|remquo)f?'
SOFT_FLOAT="^($SOFT_FLOAT)\$"

# Checks one file; prints what it found and returns 1 on any float use.
check() {
  local file=$1 syms bad code fpu
  # nm lists the symbols of every member of an archive; it warns about members
  # without symbols (Rust's metadata) on stderr, which is not an error here.
  # A symbol line is "[value] TYPE name", TYPE one letter.
  syms=$(arm-none-eabi-nm "$file" 2>/dev/null |
    awk '(NF == 3 && $2 ~ /^[A-Za-z?]$/) || (NF == 2 && $1 ~ /^[A-Za-z?]$/) { print $NF }' | sort -u)
  if [ -z "$syms" ]; then
    echo "$file: no symbols at all (bitcode only?): nothing could be checked" >&2
    return 1
  fi
  bad=$(grep -E "$SOFT_FLOAT" <<<"$syms" || true)
  # The mnemonic is the third tab-separated field of objdump's listing.
  code=$(arm-none-eabi-objdump -d "$file" 2>/dev/null | awk -F'\t' 'NF >= 3 { print $3 }')
  fpu=$(grep -E '^v[a-z]' <<<"$code" | awk '{ print $1 }' | sort | uniq -c || true)
  echo "$file: $(wc -l <<<"$syms") symbols, $(wc -l <<<"$code") instructions"
  if [ -n "$bad" ] || [ -n "$fpu" ]; then
    [ -z "$bad" ] || printf 'soft-float symbols:\n%s\n' "$bad" >&2
    [ -z "$fpu" ] || printf 'FPU instructions:\n%s\n' "$fpu" >&2
    echo "$file: FLOATING POINT FOUND" >&2
    return 1
  fi
}

# Assembles objects that use float and one that uses only the allowed
# integer helpers, and checks that the verdicts are right.
self_test() {
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' EXIT
  printf '.syntax unified\n.thumb\n%s\n' 'bl __aeabi_lmul' 'bl __aeabi_ldivmod' 'bl __aeabi_uidivmod' \
    'bl __divmoddi4' 'bl __aeabi_memcpy' >"$dir/int.s"
  arm-none-eabi-as -o "$dir/int.o" "$dir/int.s"
  check "$dir/int.o" >/dev/null || { echo "self-test: integer helpers were flagged" >&2; return 1; }
  local sym
  for sym in __aeabi_fadd __aeabi_dmul __aeabi_i2f __aeabi_ul2d __aeabi_f2iz __aeabi_dcmplt \
    __addsf3 __muldf3 __divsf3 __fixsfsi __floatsisf __floatundidf __extendsfdf2 __truncdfsf2 \
    __ltsf2 __powidf2 sqrtf floor; do
    printf '.syntax unified\n.thumb\nbl %s\n' "$sym" >"$dir/f.s"
    arm-none-eabi-as -o "$dir/f.o" "$dir/f.s"
    if check "$dir/f.o" >/dev/null 2>&1; then
      echo "self-test: $sym was not flagged" >&2
      return 1
    fi
  done
  printf '.syntax unified\n.thumb\n.fpu fpv4-sp-d16\nvadd.f32 s0, s0, s1\n' >"$dir/v.s"
  arm-none-eabi-as -mcpu=cortex-m4 -o "$dir/v.o" "$dir/v.s"
  if check "$dir/v.o" >/dev/null 2>&1; then
    echo "self-test: an FPU instruction was not flagged" >&2
    return 1
  fi
  echo "self-test: float helpers and FPU instructions are caught, integer helpers pass"
}

if [ "${1:-}" = --self-test ]; then
  self_test
  exit
fi
[ $# -gt 0 ] || { echo "usage: $0 FILE... | --self-test" >&2; exit 2; }
status=0
for f in "$@"; do
  check "$f" || status=1
done
exit $status
