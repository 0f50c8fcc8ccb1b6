#!/bin/sh
# Renders the images of docs/camera.md, "Images through a lens" (docs/images/image-*.png), with
# `polyc image`; prints each render's summary. About 5 minutes on 2 cores.
set -eu
P=${POLYC:-build/release/tools/polyc/polyc}
O=${OUT:-docs/images}
L=lenses
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
run() { name=$1; shift; echo "== $name"; "$P" image "$@" -o "$T/$name.exr" --png "$O/$name.png"; }

# Depth of field: a checkerboard floor tilted 75 degrees, the tessar focused at 2 m.
run image-tessar-dof $L/brendel-tessar.lens --focus 2m --distance 2m --tilt 75 --scene checkerboard:24 --width 320 --spp 64
# Vignetting and resolution over the frame: a Siemens star, the double Gauss at f/2.95.
run image-dgauss-siemens $L/double-gauss.lens --focus 2m --distance 2m --scene siemens:36 --width 320 --spp 64
# A picture (PNG, sRGB) through the double Gauss.
run image-dgauss-picture $L/double-gauss.lens --focus 2m --distance 2m --scene docs/images/tradeoff.png --width 320 --spp 64
# Lateral colour: a 3 mm window at the corner (-15, -9) mm of each lens, 13x magnified.
run image-tessar-corner $L/brendel-tessar.lens --focus 2m --scene checkerboard:48 --crop=-15,-9,3 --width 200 --spp 64
run image-dgauss-corner $L/double-gauss.lens --focus 2m --scene checkerboard:48 --crop=-15,-9,3 --width 200 --spp 64
# Bokeh: dots at 6 m, the double Gauss focused at 1 m through a 6-blade iris (cat's eyes at the corners).
run image-dgauss-bokeh $L/double-gauss.lens --focus 1m --distance 6m --scene points:6x4:0.004 --blades 6 --width 240 --spp 1024 --auto-exposure
# The anamorphic's oval bokeh (round iris): the tessar behind a cylindrical converter.
run image-anamorphic-bokeh $L/tessar-anamorphic.lens --focus 1m --distance 6m --scene points:6x4:0.006 --width 240 --spp 400 --auto-exposure
# The fisheye by its polynomial: the ray at the front surface, the image circle as the domain
# (auto), degree 7 least squares; the whole frame.
run image-fisheye-ii-polynomial $L/fisheye-ii.lens --fit lsq --distance 1m --scene-width 8m --scene checkerboard:32 --width 288 --spp 16
# The fisheye by the exact inverse: a 13 mm window
# around its image circle, a checkerboard 8 m wide 1 m away (barrel distortion).
run image-fisheye-reference $L/fisheye.lens --reference --distance 1m --scene-width 8m --scene checkerboard:32 --crop 0,0,13 --width 96 --height 96 --spp 9
# Focus breathing (unit focusing: the sensor moves) at the long end of the Canon 70-200: a Siemens
# star 319.1 mm wide at 1.5 m, what the frame sees there focused at infinity, fills only 262 mm of it
# once the lens is focused at 1.5 m.
run image-zoom-long-near $L/canon-zoom.lens --zoom long --focus 1.5m --distance 1.5m --scene-width 319.1mm --scene siemens:24 --width 240 --spp 36
