"""Renders the final heap of `soilcal run aor --vtk DIR` with ParaView: the spheres drawn as
glyphs scaled by their radius and coloured by height, the base plate, and the lifted tube.

    soilcal run aor --preset quick --vtk /tmp/heap > /tmp/heap.json
    xvfb-run -a -s "-screen 0 1600x1200x24" pvbatch scripts/render_heap.py /tmp/heap docs/images/heap_paraview.png

(Debian: apt-get install paraview python3-paraview xvfb. Debian's pvbatch renders through X, so
without a display it needs xvfb-run; on a loaded machine it sometimes aborts with "bad X server
connection": run it again.) The last frame of DIR/aor_particles.pvd and DIR/aor_walls.pvd is the
final state. docs/images/heap_paraview.png is the quick preset with the default seed (1).
"""
import os
import sys

from paraview.simple import (Calculator, ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, GetScalarBar,
                             Glyph, PVDReader, Render, SaveScreenshot, Show)


def main(directory, png, width=1200, height=800):
    particles = PVDReader(FileName=os.path.join(directory, "aor_particles.pvd"))
    walls = PVDReader(FileName=os.path.join(directory, "aor_walls.pvd"))
    final_time = particles.TimestepValues[-1] if particles.TimestepValues else 0.0

    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [width, height]
    view.ViewTime = final_time
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    try:  # ParaView >= 5.10 keeps the background in the palette unless told otherwise
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass

    # the spheres: a unit-diameter sphere glyph scaled by the diameter (2 x radius_m)
    height_m = Calculator(Input=particles, ResultArrayName="height_mm", Function="1000*coordsZ")
    spheres = Glyph(Input=height_m, GlyphType="Sphere")
    spheres.ScaleArray = ["POINTS", "radius_m"]
    spheres.ScaleFactor = 2.0
    spheres.GlyphMode = "All Points"
    spheres.GlyphType.ThetaResolution = 16
    spheres.GlyphType.PhiResolution = 12
    shown = Show(spheres, view)
    ColorBy(shown, ("POINTS", "height_mm"))
    lut = GetColorTransferFunction("height_mm")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    shown.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = "height (mm)"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.WindowLocation = "Any Location"
    bar.Position = [0.9, 0.3]
    bar.RangeLabelFormat = "%.0f"

    # the plate and the tube, lifted clear of the heap: grey and see-through
    tube = Show(walls, view)
    ColorBy(tube, None)
    tube.DiffuseColor = tube.AmbientColor = [0.55, 0.57, 0.6]
    tube.Opacity = 0.3

    Render(view)  # the first render resets the camera; place it after
    view.CameraFocalPoint = [0.0, 0.0, 0.035]
    view.CameraPosition = [0.0, -0.42, 0.21]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 30.0
    Render(view)
    SaveScreenshot(png, view, ImageResolution=[width, height])
    print("wrote %s (t = %.3f s)" % (png, final_time))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: pvbatch scripts/render_heap.py VTK_DIR OUT.png")
    main(sys.argv[1], sys.argv[2])
