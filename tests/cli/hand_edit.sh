#!/usr/bin/env bash
# hand_edit.sh SHERD GOOD WORK: the README's "Editing a piece by hand" on a copy of
# a good output folder GOOD. A shared outline point moved in every piece that shares
# it, `make`, `sherd verify`: PASS (each piece is checked against the outline its
# .scad has now). The same point moved back in one of them only: verify FAILs and
# names exactly the pieces that share the point.
set -u
sherd=$1 good=$2 work=$3
rm -rf "$work"; mkdir -p "$(dirname "$work")"; cp -a "$good" "$work"
# The point shared by the most pieces, moved by 0.3° along the surface in each .scad.
python3 - "$work" > "$work.edit" <<'PY' || { echo "cannot edit the .scad files"; exit 1; }
import json, math, os, re, sys
out = sys.argv[1]
plan = json.load(open(os.path.join(out, "plan.json")))
key = lambda v: tuple(round(c, 7) for c in v)
shared = {}
for p in plan["pieces"]:
    if p["holds_material"]:
        for j, v in enumerate(p["outline"]):
            shared.setdefault(key(v), []).append((p["name"], j, v))
corners = max(shared.values(), key=len)
assert len(corners) >= 2, "no shared point"
v = corners[0][2]
t = [v[1], -v[0], 0] if abs(v[2]) < 0.9 else [0, v[2], -v[1]]   # a tangent
n = math.sqrt(sum(c * c for c in t)); a = math.radians(0.3)
w = [math.cos(a) * v[i] + math.sin(a) * t[i] / n for i in range(3)]
for name, j, _ in corners:
    path = os.path.join(out, "scad", name + ".scad")
    text = open(path).read()
    new, count = re.subn(r"(?m)^p%d = \[[^\]]*\];" % j, "p%d = [%.9f, %.9f, %.9f];" % (j, *w), text)
    assert count == 1, (path, j)
    open(path, "w").write(new)
print(" ".join(name for name, _, _ in corners), corners[0][0], corners[0][1])
PY
read -r -a edited < <(head -n 1 "$work.edit" | cut -d' ' -f1-$(( $(wc -w < "$work.edit") - 2 )))
first=$(awk '{print $(NF-1)}' "$work.edit")
echo "moved a point shared by ${edited[*]}"
PATH="$(dirname "$sherd"):$PATH" make -s -C "$work" -j2 > "$work.make.log" 2>&1 || { echo "make failed"; tail "$work.make.log"; exit 1; }
for p in "${edited[@]}"; do grep -q "render $p" "$work.make.log" || { echo "make did not render $p"; cat "$work.make.log"; exit 1; }; done
log=$("$sherd" verify "$work" 2>&1) || { echo "verify failed after the documented edit:"; printf '%s\n' "$log" | grep -v " ok$"; exit 1; }
echo "ok: the edit in all ${#edited[@]} pieces passes: $(printf '%s\n' "$log" | grep -o 'PASS.*apart')"
# Back in one piece only: the neighbours no longer meet there.
cp -p "$good/scad/$first.scad" "$work/scad/$first.scad" && touch "$work/scad/$first.scad"
PATH="$(dirname "$sherd"):$PATH" make -s -C "$work" -j2 > "$work.make2.log" 2>&1 || { echo "make failed"; tail "$work.make2.log"; exit 1; }
log=$("$sherd" verify "$work" 2>&1) && { echo "verify passed a point moved in some pieces only"; exit 1; }
named=$(printf '%s\n' "$log" | grep "outline point its neighbours share" | awk '{print $2}' | sort | tr '\n' ' ')
want=$(printf '%s\n' "${edited[@]}" | sort | tr '\n' ' ')
[ "$named" = "$want" ] || { echo "verify named [$named], expected [$want]:"; printf '%s\n' "$log"; exit 1; }
printf '%s\n' "$log" | grep -m1 "not in $first" > /dev/null || { echo "the message does not say which piece lacks the move"; printf '%s\n' "$log"; exit 1; }
echo "ok: moved in some only, verify names $named: $(printf '%s\n' "$log" | grep -m1 'outline point')"
