#include "render/mesh.h"

#include <cmath>

namespace gso::render {
namespace {

void addVertex(Mesh& m, float px, float py, float pz, float nx, float ny, float nz) {
  m.vertices.insert(m.vertices.end(), {px, py, pz, nx, ny, nz});
}

}  // namespace

Mesh makeUvSphere(int stacks, int slices) {
  Mesh m;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = M_PI * i / stacks;  // from the +z pole down
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2.0 * M_PI * j / slices;
      const float x = static_cast<float>(std::sin(theta) * std::cos(phi));
      const float y = static_cast<float>(std::sin(theta) * std::sin(phi));
      const float z = static_cast<float>(std::cos(theta));
      addVertex(m, x, y, z, x, y, z);
    }
  }
  const uint32_t row = slices + 1;
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = i * row + j, b = a + row;
      if (i != 0) m.indices.insert(m.indices.end(), {a, b, a + 1});
      if (i != stacks - 1) m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
    }
  }
  return m;
}

Mesh makeCylinder(int slices) {
  Mesh m;
  for (int j = 0; j <= slices; ++j) {  // side: two rings
    const double phi = 2.0 * M_PI * j / slices;
    const float c = static_cast<float>(std::cos(phi)), s = static_cast<float>(std::sin(phi));
    addVertex(m, c, s, -1, c, s, 0);
    addVertex(m, c, s, 1, c, s, 0);
  }
  for (int j = 0; j < slices; ++j) {
    const uint32_t a = 2 * j;
    m.indices.insert(m.indices.end(), {a, a + 2, a + 1, a + 1, a + 2, a + 3});
  }
  for (int cap = 0; cap < 2; ++cap) {
    const float z = cap == 0 ? -1.0f : 1.0f;
    const uint32_t centre = static_cast<uint32_t>(m.vertexCount());
    addVertex(m, 0, 0, z, 0, 0, z);
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2.0 * M_PI * j / slices;
      addVertex(m, static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)), z, 0, 0, z);
    }
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = centre + 1 + j;
      if (cap == 0) {
        m.indices.insert(m.indices.end(), {centre, a + 1, a});
      } else {
        m.indices.insert(m.indices.end(), {centre, a, a + 1});
      }
    }
  }
  return m;
}

}  // namespace gso::render
