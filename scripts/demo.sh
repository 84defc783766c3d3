#!/usr/bin/env bash
# The main job on the built-in sample: a synthetic scene with exact ground
# truth, reconstructed as a metric 3D scene and scored against that truth.
set -euo pipefail
bin="$1"
out="$2"
mkdir -p "$out"
"$bin" synth -o "$out/sample" --scenes 1 --seed 7 --min-objects 4 --max-objects 5 --force >/dev/null
frame="$out/sample/scene_0000"
"$bin" scene "$frame" -o "$out/scene" --force
"$bin" eval scene --gt "$frame/gt.json" --pred "$out/scene/scene.json"
echo
echo "spatialpin demo: done."
echo "  input frame:       $frame/  (rgb.png, depth.png, camera.json, masks/, meshes/, gt.json)"
echo "  3D scene:          $out/scene/scene.json"
echo "  VLM context:       $out/scene/context.txt"
echo "  axes image:        $out/scene/axes.png"
echo "  placed meshes:     $out/scene/scene.glb (open in Blender or any glTF viewer)"
