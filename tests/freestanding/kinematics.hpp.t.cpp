// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/kinematics.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/kinematics.hpp>

template vpf::Pose2<float> vpf::integrate_unicycle(const vpf::Pose2<float>&,
                                                   const vpf::Command<float>&, float) noexcept;
template vpf::Pose2<double> vpf::integrate_unicycle(const vpf::Pose2<double>&,
                                                    const vpf::Command<double>&, double) noexcept;
template vpf::Command<float> vpf::saturate_wheels(const vpf::Command<float>&, float,
                                                  float) noexcept;
template vpf::Command<double> vpf::limit_acceleration(const vpf::Command<double>&,
                                                      const vpf::Command<double>&, double, double,
                                                      double) noexcept;
