#!/usr/bin/env bash
# Regenerates the README's figures in docs/figures from the release binary (the replay's
# screenshots come from the browser test: target/tmp/replay-*.png after `cargo test --release
# -p gvdeploy-cli --test browser_cli`; scaling.svg from scripts/scaling.py).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked -p gvdeploy-cli
g=target/release/gvdeploy
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
$g run --out "$tmp/paper" --quiet --animate docs/figures/paper.gif >/dev/null
cp "$tmp/paper/fig3.png" docs/figures/fig3.png
cp "$tmp/paper/fig4.png" docs/figures/fig4.png
$g run examples/fleet20.toml --out "$tmp/fleet20" --quiet >/dev/null
cp "$tmp/fleet20/fig3.png" docs/figures/fleet20.png
$g run examples/range.toml --out "$tmp/range" --quiet >/dev/null
cp "$tmp/range/fig3.png" docs/figures/range.png
$g run examples/coverage.toml --out "$tmp/coverage" --quiet >/dev/null
cp "$tmp/coverage/fig3.png" docs/figures/coverage.png
cp "$tmp/coverage/coverage.png" docs/figures/coverage_cost.png
$g cells --input examples/fig1.json --svg docs/figures/fig1.svg >/dev/null
$g design --svg docs/figures/fig2.svg >/dev/null
$g sweep examples/paper.toml --runs 1000 --out "$tmp/sweep" --quiet >/dev/null
cp "$tmp/sweep/margins.png" docs/figures/sweep_margins.png
for t in 13 30; do
  shot="target/tmp/replay-${t}s.png"
  [ -f "$shot" ] && cp "$shot" "docs/figures/replay_${t}s.png"
done
echo "wrote docs/figures"
