# Reads a callgrind output file and prints "TOTAL SPAN": the total
# instructions counted, and the inclusive cost of the calls to the span loops
# (fixel::raster::traverse::span). After each `calls=` line comes the call's
# position and its inclusive Ir; names appear once per id.
/^c?fn=\(/ {
  id = $1; sub(/^c?fn=/, "", id)
  name = $0; sub(/^[^ ]* ?/, "", name)
  if (name != "") names[id] = name
  if ($0 ~ /^cfn=/) callee = id
}
/^totals:/ { total = $2 }
/^calls=/ { getline; if (names[callee] ~ /traverse::span/) span += $NF }
END { print total, span + 0 }
