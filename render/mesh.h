// Triangle meshes generated once per renderer and reused with per-draw model matrices.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gso::render {

struct Mesh {
  std::vector<float> vertices;    // interleaved position (3) and normal (3)
  std::vector<uint32_t> indices;  // counter-clockwise triangles seen from outside
  static constexpr int kFloatsPerVertex = 6;
  size_t vertexCount() const { return vertices.size() / kFloatsPerVertex; }
};

// Unit sphere centred at the origin.
Mesh makeUvSphere(int stacks, int slices);
// Cylinder of radius 1 along z from -1 to 1 with flat end caps (caps have their own vertices for sharp
// normals).
Mesh makeCylinder(int slices);

}  // namespace gso::render
