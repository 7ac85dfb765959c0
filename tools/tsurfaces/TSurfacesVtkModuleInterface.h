/*=========================================================================
 *
 *  Copyright NumFOCUS
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         https://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/
#ifndef TSurfacesVtkModuleInterface_h
#define TSurfacesVtkModuleInterface_h

// The plain-C boundary between the tool and its VTK module (tsurfaces-vtk, tools/tsurfaces/vtk/): the tool loads the
// module only when a run asks for what VTK does (.vtp, .stl or .ply files, --render), so that every other run starts
// without VTK's libraries (25 MiB of resident memory and 30 ms at start-up when linked in). Only numbers and arrays
// cross it; no ITK or VTK type does.

#include <cstddef>
#include <cstdint>

extern "C"
{
  /** A mesh as flat arrays: `pointCount` points of 3 coordinates (physical, LPS) with one model id each; cell c has
   * the point ids cellPoints[cellOffsets[c] .. cellOffsets[c + 1]) (1: a vertex, 2: a line segment, 3: a triangle)
   * and model id cellModels[c]. */
  struct TSurfacesFlatMesh
  {
    std::size_t           pointCount;
    const double *        coordinates;
    const double *        pointModels;
    std::size_t           cellCount;
    const std::uint64_t * cellOffsets;
    const std::uint64_t * cellPoints;
    const double *        cellModels;
  };

  /** A 3D image of floats in x-fastest order with its geometry (direction row-major, ITK's), the voxel the slices
   * pass through and the grey range mapped to black .. white. */
  struct TSurfacesFlatImage
  {
    std::size_t   size[3];
    double        origin[3];
    double        spacing[3];
    double        direction[9];
    const float * pixels;
    long          centre[3];
    double        greyLow;
    double        greyHigh;
  };

  /** Writes `mesh` as `extension` (".vtp", ".stl" or ".ply") to `path`; 0 on success, else the reason in `error`. */
  using TSurfacesVtkWriteMesh = int (*)(const TSurfacesFlatMesh * mesh,
                                        const char *              extension,
                                        const char *              path,
                                        char *                    error,
                                        std::size_t               errorSize);
  /** Renders the surface over the image's slices into the PNG `path`, `width` × `width`/2 pixels; 0 on success. */
  using TSurfacesVtkRender = int (*)(const TSurfacesFlatMesh *  mesh,
                                     const TSurfacesFlatImage * image,
                                     const char *               path,
                                     int                        width,
                                     char *                     error,
                                     std::size_t                errorSize);
  /** Reads the points of the VTK XML polydata file `path` (any encoding) into `*coordinates` (x, y, z a point,
   * allocated with malloc; the caller frees it) and `*count`; 0 on success. */
  using TSurfacesVtkReadPoints =
    int (*)(const char * path, double ** coordinates, std::size_t * count, char * error, std::size_t errorSize);
  /** VTK's version, e.g. "9.1.0". */
  using TSurfacesVtkVersion = const char * (*)();
}

/** The names the module exports. */
#define TSURFACES_VTK_WRITE_MESH "tsurfaces_vtk_write_mesh"
#define TSURFACES_VTK_RENDER "tsurfaces_vtk_render"
#define TSURFACES_VTK_VERSION "tsurfaces_vtk_version"
#define TSURFACES_VTK_READ_POINTS "tsurfaces_vtk_read_points"

#endif
