// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Elementary planar potential flows of the paper (eqs 1-9): the velocity each induces at a
/// point. Pure functions; strengths in m^2/s (source/vortex/doublet) or m/s (uniform).
/// At the singular point itself every function returns a zero vector (never NaN).

#include <vpf/types.hpp>

namespace vpf::flow {

namespace detail {
/// Relative position and its squared length, or false at (or numerically at) the centre.
template <class T>
bool relative(const Vec2<T>& p, const Vec2<T>& center, Vec2<T>& d, T& r2) noexcept {
  d = p - center;
  r2 = d.squaredNorm();
  return std::isfinite(r2) && r2 > T(1e-12);
}
}  // namespace detail

/// Uniform flow of speed U [m/s] in direction alpha [rad] (eq. 1): the same velocity everywhere.
template <class T>
Vec2<T> uniform(T speed, T direction) noexcept {
  return speed * unit(direction);
}

/// Source (strength > 0) or sink (< 0) at `center` (eqs 2-3): radial velocity m/(2 pi r).
template <class T>
Vec2<T> source(const Vec2<T>& p, const Vec2<T>& center, T strength) noexcept {
  Vec2<T> d;
  T r2;
  if (!detail::relative(p, center, d, r2)) {
    return Vec2<T>::Zero();
  }
  return (strength / (T(2) * kPi<T> * r2)) * d;
}

/// Point vortex of circulation Gamma at `center` (eqs 4-5): tangential velocity
/// Gamma/(2 pi r), counter-clockwise for Gamma > 0.
template <class T>
Vec2<T> vortex(const Vec2<T>& p, const Vec2<T>& center, T circulation) noexcept {
  Vec2<T> d;
  T r2;
  if (!detail::relative(p, center, d, r2)) {
    return Vec2<T>::Zero();
  }
  return (circulation / (T(2) * kPi<T> * r2)) * perp(d);
}

/// Spiral vortex: a source and a vortex at the same point (eqs 7-9).
template <class T>
Vec2<T> spiral_vortex(const Vec2<T>& p, const Vec2<T>& center, T strength, T circulation) noexcept {
  return source(p, center, strength) + vortex(p, center, circulation);
}

/// Doublet of strength kappa [m^3/s] at `center`, axis along `direction` (eq. 6).
/// Potential phi = -kappa cos(theta)/(2 pi r) with theta from the axis.
template <class T>
Vec2<T> doublet(const Vec2<T>& p, const Vec2<T>& center, T strength, T direction) noexcept {
  Vec2<T> d;
  T r2;
  if (!detail::relative(p, center, d, r2)) {
    return Vec2<T>::Zero();
  }
  // rotate into the doublet frame, differentiate phi, rotate back
  const Vec2<T> q = rotate(d, -direction);
  const T k = strength / (T(2) * kPi<T> * r2 * r2);
  const Vec2<T> u(k * (q.x() * q.x() - q.y() * q.y()), k * (T(2) * q.x() * q.y()));
  return rotate(u, direction);
}

}  // namespace vpf::flow
