#!/usr/bin/env bash
# The paper's hierarchical fracture presets (Fig. 6b, 6e, 10), as pattern maps
# side by side: out/paper-patterns/index.html (and one SVG each).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sherd=${SHERD:-$root/build/src/app/sherd}
out=${1:-$root/out/paper-patterns}
mkdir -p "$out"
cells=""
for preset in fig6b fig6e fig10; do
  # A puzzle config: the preset's pattern on the bundled urn (the pattern stage reads no mesh).
  python3 - "$root/examples/patterns/$preset.json" "$root/examples/saltdean-urn/profile.json" "$out/$preset" \
    > "$out/$preset.json" <<'PY'
import json, sys
preset = json.load(open(sys.argv[1]))
preset.update({"name": sys.argv[1].rsplit("/", 1)[-1][:-5], "input": sys.argv[2], "output": sys.argv[3]})
print(json.dumps(preset, indent=1))
PY
  "$sherd" pattern "$out/$preset.json"
  cp "$out/$preset/pattern.svg" "$out/$preset.svg"
  params=$(python3 -c "import json;h=json.load(open('$out/$preset.json'))['pattern']['hierarchical'];print(', '.join(f'{k} {v}' for k,v in h.items()))")
  cells="$cells<figure><img src=\"$preset.svg\" width=\"600\"><figcaption>$preset: $params</figcaption></figure>"
done
cat > "$out/index.html" <<HTML
<!doctype html><meta charset="utf-8"><title>sherd: the paper's fracture patterns</title>
<style>body{font-family:sans-serif} figure{display:inline-block;margin:8px} figcaption{text-align:center}</style>
<h1>Hierarchical fracture presets (paper Fig. 6b, 6e, 10), 16 pieces, r = 4</h1>
$cells
HTML
echo "paper patterns: $out/index.html"
