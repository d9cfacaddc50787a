// Helpers of the product's tests (they need the product's components).
#pragma once

#include <cstdint>
#include <string>

#include "components/mano_params.hpp"
#include "components/object_mesh.hpp"
#include "engine/entity_record.hpp"
#include "systems/synth/synthetic_clip.hpp"
#include "test_util.hpp"

namespace freehoi::test {

// Gives `e` every catalog component, with sizes and values that depend on `seed` (so entities
// differ) and cover every field kind: empty and non-empty ragged rows, strings with non-ASCII
// bytes, string lists with empty strings.
void fill_every_component(EntityRecord& e, std::uint64_t seed);

// A closed triangle mesh of a sphere centred at the origin (icosahedron subdivided `levels`
// times, outward faces), radius in m.
ObjectMesh sphere_mesh(double radius_m, int levels);
// An axis-aligned box from lo to hi (metres): 8 vertices, 12 outward counter-clockwise faces.
ObjectMesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi);

// Mean over the 15 finger joints of the angle between a's and b's rotations (axis-angle
// hand_pose), degrees.
double joint_angle_deg(const ManoParams& a, const ManoParams& b);
// The sphere, written as an OBJ file.
void write_sphere_obj(const std::string& path, double radius_m, int levels);

// An object store as import-meshes makes it, at dir/objects, from dir/meshes/ball.obj (a sphere
// of `radius_m` and `levels`) sampled at `points` points. Returns the import's failure count.
std::size_t import_ball_store(const TempDir& dir, double radius_m, int levels, int points);

// Synthetic clips through construct, as the reconstruction tests start: `syn` (its out_dir
// set to dir/clips) written with synth-clips' adapter files, then construct with mask files
// into dir/con. Returns the number of clips construct paired.
std::size_t construct_synthetic_clips(const TempDir& dir, SyntheticDatasetOptions& syn);

}  // namespace freehoi::test
