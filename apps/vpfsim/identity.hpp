// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Content hashes (SHA-256, OpenSSL's libcrypto) and the identity of the binary that wrote a
/// run. "Same scenario, seed and binary give byte-identical outputs": these fields are what
/// "same binary" is checked against by --resume and merge, and what a reader of manifest.json
/// cites. The field names are documented once, in docs/run-directory.md (issue #16).

#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "fsutil.hpp"
#include "json.hpp"

#include <openssl/evp.h>

#ifndef VPF_VERSION_STRING
#define VPF_VERSION_STRING "unknown"
#endif

namespace vpfsim {

/// SHA-256 over data fed in pieces (the trajectory of a seed is hashed while it streams out).
class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), &EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1) {
      throw std::runtime_error("SHA-256 is not available from libcrypto");
    }
  }

  void update(std::string_view data) {
    if (!data.empty()) {
      EVP_DigestUpdate(ctx_.get(), data.data(), data.size());
    }
  }

  /// `sha256:<64 hex digits>`; the object is spent afterwards.
  std::string hex() {
    std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
    unsigned int len = 0;
    EVP_DigestFinal_ex(ctx_.get(), md.data(), &len);
    static const char* digits = "0123456789abcdef";
    std::string out = "sha256:";
    for (unsigned int i = 0; i < len; ++i) {
      out += digits[md[i] >> 4U];
      out += digits[md[i] & 15U];
    }
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx_;
};

inline std::string sha256_hex(std::string_view data) {
  Sha256 h;
  h.update(data);
  return h.hex();
}

/// SHA-256 of a file's bytes, read in pieces; nullopt when it cannot be read.
inline std::optional<std::string> sha256_file(const fs::path& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) {
    return std::nullopt;
  }
  Sha256 h;
  std::array<char, 65536> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f.get())) > 0) {
    h.update(std::string_view(buf.data(), n));
  }
  if (std::ferror(f.get()) != 0) {
    return std::nullopt;
  }
  return h.hex();
}

/// Who wrote a run: the vpf version, the git commit the binary was built from (empty when it
/// was not built from a git checkout; `dirty` when the checkout had uncommitted changes) and
/// the SHA-256 of the executable itself, which is what decides "same binary".
struct BinaryIdentity {
  std::string version = VPF_VERSION_STRING;
  std::string commit;  ///< 40 hex digits, or "" when unknown
  bool dirty = false;
  std::string sha256;  ///< `sha256:<hex>` of the executable, or "" when it cannot be read

  /// {"vpf_version", "commit", "commit_dirty", "executable_sha256"}: manifest.json's `binary`.
  [[nodiscard]] Json to_json() const {
    Json j = Json::object();
    j["vpf_version"] = Json(version);
    j["commit"] = commit.empty() ? Json(nullptr) : Json(commit);
    j["commit_dirty"] = commit.empty() ? Json(nullptr) : Json(dirty);
    j["executable_sha256"] = sha256.empty() ? Json(nullptr) : Json(sha256);
    return j;
  }

  /// Reads the object to_json() wrote; nullopt when `j` is not one (a run of an older vpfsim).
  static std::optional<BinaryIdentity> from_json(const Json* j) {
    if (j == nullptr || !j->is_object()) {
      return std::nullopt;
    }
    BinaryIdentity b;
    b.version = json_string(j, "vpf_version").value_or("");
    b.commit = json_string(j, "commit").value_or("");
    b.dirty = json_bool(j, "commit_dirty").value_or(false);
    b.sha256 = json_string(j, "executable_sha256").value_or("");
    if (b.version.empty() || b.sha256.empty()) {
      return std::nullopt;
    }
    return b;
  }

  /// One line for messages: "vpf 0.1.0, commit 1234abcd (dirty), sha256:89ab…".
  [[nodiscard]] std::string describe() const {
    std::string out = "vpf " + version;
    out += commit.empty() ? ", commit unknown" : ", commit " + commit.substr(0, 12);
    if (!commit.empty() && dirty) {
      out += " (dirty)";
    }
    out += ", executable " + (sha256.empty() ? std::string("unreadable") : sha256.substr(0, 23));
    return out;
  }

  /// Same binary: the executable's hash decides (the version and commit only describe it).
  [[nodiscard]] bool same_binary(const BinaryIdentity& o) const {
    return !sha256.empty() && sha256 == o.sha256;
  }
};

/// The identity of the running executable (/proc/self/exe), computed once per process.
BinaryIdentity self_identity();

}  // namespace vpfsim
