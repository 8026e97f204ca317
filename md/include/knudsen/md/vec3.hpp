#pragma once
// A 3-vector of doubles: positions, velocities, unit normals. Plain data, no hidden work.

#include <cmath>

namespace knudsen::md {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  constexpr double& operator[](int axis) { return axis == 0 ? x : (axis == 1 ? y : z); }
  constexpr double operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }

  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
};

// Component Axis of v, chosen at compile time (no branch on the axis in hot code).
template <int Axis>
constexpr double& component(Vec3& v) {
  if constexpr (Axis == 0)
    return v.x;
  else if constexpr (Axis == 1)
    return v.y;
  else
    return v.z;
}
template <int Axis>
constexpr double component(const Vec3& v) {
  if constexpr (Axis == 0)
    return v.x;
  else if constexpr (Axis == 1)
    return v.y;
  else
    return v.z;
}

constexpr Vec3 operator+(Vec3 a, const Vec3& b) {
  return a += b;
}
constexpr Vec3 operator-(Vec3 a, const Vec3& b) {
  return a -= b;
}
constexpr Vec3 operator*(double s, Vec3 a) {
  return a *= s;
}
constexpr Vec3 operator*(Vec3 a, double s) {
  return a *= s;
}
constexpr double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr double norm2(const Vec3& a) {
  return dot(a, a);
}
inline double norm(const Vec3& a) {
  return std::sqrt(norm2(a));
}

}  // namespace knudsen::md
