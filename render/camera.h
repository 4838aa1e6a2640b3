// Camera and transform math shared by the GL renderer and tests (GL-free, so it is testable without OSMesa).
// Matrices follow the OpenGL conventions: column vectors, right-handed view space looking down -z,
// clip-space depth in [-1, 1].
#pragma once

#include <Eigen/Geometry>

#include "core/scene_description.h"
#include "render/render_params.h"

namespace gso::render {

struct CameraView {
  Eigen::Vector3d eye, target, up;
  Eigen::Matrix4d view;        // world -> eye
  Eigen::Matrix4d projection;  // eye -> clip
  Eigen::Matrix4d viewProjection() const { return projection * view; }
};

Eigen::Matrix4d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);
Eigen::Matrix4d perspective(double fov_y_rad, double aspect, double z_near, double z_far);
Eigen::Matrix4d orthographic(double left, double right, double bottom, double top, double z_near, double z_far);

// The camera for one frame: a pure function of the parameters and the scene's focus point.
CameraView cameraFor(const CameraParams& p, const SceneDescription& scene, double aspect);

// Model matrix of a primitive: unit sphere scaled by radius; unit cylinder (radius 1, z in [-1, 1]) scaled by
// radius and half_length; Segment as a cylinder of `radius` from a to b.
Eigen::Matrix4d modelMatrix(const Primitive& prim);
// A sphere enclosing the primitive: its centre [m] in xyz and its radius [m] in w.
Eigen::Vector4d boundingSphere(const Primitive& prim);

}  // namespace gso::render
