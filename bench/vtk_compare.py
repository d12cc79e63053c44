"""Times VTK's CPU ray caster (vtkFixedPointVolumeRayCastMapper) on a raw byte volume.

Usage: vtk_compare.py RAW NX NY NZ LABEL TFN [frames]

RAW is the output of `hdftobytes`: NX*NY*NZ unsigned bytes, x slowest, z fastest (the
bytes VFleet renders). VTK image data is x fastest, so the array is given to VTK with
dimensions (NZ, NY, NX): same data, axes swapped (the picture's orientation does not
matter for timing). TFN picks the transfer function:
  sample  like legacy/sample.tfn: clear below 74, opacity rising to 1 at 253,
          blue -> green -> red
  ramp    like render_bench's synthetic table: clear below 40, colour (v, 255-v, 160),
          opacity v/4/255
Shading on (ambient 0.6, diffuse 1, specular 0), linear interpolation, perspective camera
framing the volume like VFleet's Camera::for_bbox (15 degrees, distance 5 x largest
extent), 512x512 offscreen window. A few warm-up frames, then `frames` frames timed with
perf_counter, the camera's azimuth turning 1 degree per frame; prints the median ms per
frame for 1 and 2 threads, one line per thread count:
  VTK <LABEL> threads <n> median <ms> ms/frame
and, as a sanity check, the share of non-black pixels in the last frame.
"""
import sys
import time

import numpy as np
import vtk
from vtk.util.numpy_support import numpy_to_vtk

SIZE = 512
WARMUP = 3


def transfer(kind):
    """Colour and opacity functions over byte values 0..255."""
    col = vtk.vtkColorTransferFunction()
    op = vtk.vtkPiecewiseFunction()
    if kind == "sample":
        op.AddPoint(0, 0.0)
        op.AddPoint(73, 0.0)
        op.AddPoint(74, 2 / 255)
        op.AddPoint(253, 1.0)
        op.AddPoint(255, 1.0)
        col.AddRGBPoint(0, 0, 0, 1)
        col.AddRGBPoint(131, 0, 0, 1)
        col.AddRGBPoint(145, 0, 1, 0)
        col.AddRGBPoint(186, 0, 1, 0)
        col.AddRGBPoint(197, 1, 0, 0)
        col.AddRGBPoint(255, 1, 0, 0)
    elif kind == "ramp":
        op.AddPoint(0, 0.0)
        op.AddPoint(39, 0.0)
        op.AddPoint(40, 40 / 4 / 255)
        op.AddPoint(255, 255 / 4 / 255)
        col.AddRGBPoint(0, 0, 1, 160 / 255)
        col.AddRGBPoint(255, 1, 0, 160 / 255)
    else:
        sys.exit(f"unknown transfer function {kind!r}")
    return col, op


def main():
    raw, nx, ny, nz, label, tfn = sys.argv[1:7]
    frames = int(sys.argv[7]) if len(sys.argv) > 7 else 15
    nx, ny, nz = int(nx), int(ny), int(nz)
    data = np.fromfile(raw, dtype=np.uint8)
    assert data.size == nx * ny * nz, f"{raw}: {data.size} bytes, want {nx}x{ny}x{nz}"

    img = vtk.vtkImageData()
    img.SetDimensions(nz, ny, nx)  # z fastest in the file = VTK's fastest axis
    img.SetSpacing(1, 1, 1)
    arr = numpy_to_vtk(data, deep=1, array_type=vtk.VTK_UNSIGNED_CHAR)
    arr.SetName("v")
    img.GetPointData().SetScalars(arr)

    col, op = transfer(tfn)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(col)
    prop.SetScalarOpacity(op)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    prop.SetAmbient(0.6)
    prop.SetDiffuse(1.0)
    prop.SetSpecular(0.0)

    mapper = vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputData(img)
    # Full quality every frame: no automatic coarsening, one sample per voxel length.
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetSampleDistance(1.0)
    mapper.SetImageSampleDistance(1.0)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    ren = vtk.vtkRenderer()
    ren.AddVolume(volume)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(SIZE, SIZE)
    win.AddRenderer(ren)

    # Camera like VFleet's Camera::for_bbox: look at the centre along -z from 5 x extent.
    ext = max(nx, ny, nz) - 1
    c = ((nz - 1) / 2, (ny - 1) / 2, (nx - 1) / 2)
    cam = ren.GetActiveCamera()
    cam.SetFocalPoint(*c)
    cam.SetPosition(c[0], c[1], c[2] + 5 * ext)
    cam.SetViewUp(0, 1, 0)
    cam.SetViewAngle(15)
    cam.SetClippingRange(0.01 * 5 * ext, 1.5 * 5 * ext + ext)

    win.Render()
    print(f"VTK {vtk.vtkVersion.GetVTKVersion()} mapper {mapper.GetClassName()} "
          f"window {win.GetClassName()} {label} dims {nx}x{ny}x{nz} {SIZE}x{SIZE} tfn {tfn}",
          flush=True)
    assert mapper.GetClassName() == "vtkFixedPointVolumeRayCastMapper"
    for threads in (1, 2):
        mapper.SetNumberOfThreads(threads)
        for _ in range(WARMUP):
            cam.Azimuth(1)
            win.Render()
        times = []
        for _ in range(frames):
            cam.Azimuth(1)
            t = time.perf_counter()
            win.Render()
            times.append((time.perf_counter() - t) * 1e3)
        print(f"VTK {label} threads {mapper.GetNumberOfThreads()} "
              f"median {float(np.median(times)):.2f} ms/frame", flush=True)
    # Sanity check (after timing): share of pixels the volume covered in the last frame.
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.Update()
    from vtk.util.numpy_support import vtk_to_numpy
    px = vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars())
    print(f"VTK {label} non-black pixels {100 * np.mean(px.max(axis=1) > 0):.1f}%", flush=True)


if __name__ == "__main__":
    main()
