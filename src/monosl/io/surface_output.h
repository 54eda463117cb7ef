#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "monosl/surface/height_grid.h"
#include "monosl/surface/landing.h"
#include "monosl/surface/plane_estimate.h"
#include "monosl/surface/point_cloud.h"
#include "monosl/surface/surface_measurement.h"

namespace monosl::io {

// Binary little-endian PLY readable by Open3D, PCL and MeshLab: x y z
// (float, mm) with the stripe index (`plane`), `intensity` and `frame` per point.
void WriteCloudPly(const std::string& path, const std::vector<surface::CloudPoint>& cloud);
// The height grid as a triangle mesh (PLY): a vertex per node with data
// support, two triangles per cell whose four nodes all have support.
void WriteGridMeshPly(const std::string& path, const surface::HeightGrid& grid);
// 32-bit float TIFF of the heights (mm); nodes without support are NaN.
void WriteGridTiff(const std::string& path, const surface::HeightGrid& grid);
// A colour-coded PNG of the heights for a person to look at (turbo colour
// map from the lowest to the highest supported node, black without data).
void WriteGridPng(const std::string& path, const surface::HeightGrid& grid);
// The edge mask, 8-bit (PNG or TIFF by the extension), node for node like
// the heights: 255 where the node's cells straddle a step, 0 elsewhere.
void WriteGridEdges(const std::string& path, const surface::HeightGrid& grid);

nlohmann::json PlaneToJson(const surface::PlaneEstimate& plane);
nlohmann::json LandingToJson(const surface::LandingAssessment& landing);
nlohmann::json GridToJson(const surface::HeightGrid& grid);
// The whole measurement (docs/formats.md "monosl surface"): the plane, one
// entry per image (named by `images`), the grid and the landing verdict.
nlohmann::json SurfaceToJson(const surface::SurfaceMeasurement& m, const std::vector<std::string>& images);

}  // namespace monosl::io
