/// @file
/// @brief Small 3-vector helpers for the contact kernels (no allocation, inlined).
#pragma once
#include <cmath>

namespace tumbler::dem {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};
inline Vec3   operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3   operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3   operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3   cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3   load3(const double *p) { return {p[0], p[1], p[2]}; }
inline void   store3(double *p, Vec3 a)
{
  p[0] = a.x;
  p[1] = a.y;
  p[2] = a.z;
}
inline void add3(double *p, Vec3 a)
{
  p[0] += a.x;
  p[1] += a.y;
  p[2] += a.z;
}

} // namespace tumbler::dem
