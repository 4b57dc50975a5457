// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "identity.hpp"

#include "vpf_git_commit.hpp"  // generated at build time by cmake/git_commit.cmake

namespace vpfsim {

BinaryIdentity self_identity() {
  static const BinaryIdentity self = [] {
    BinaryIdentity b;
    b.commit = VPF_GIT_COMMIT;
    b.dirty = VPF_GIT_DIRTY != 0;
    b.sha256 = sha256_file("/proc/self/exe").value_or("");
    return b;
  }();
  return self;
}

}  // namespace vpfsim
