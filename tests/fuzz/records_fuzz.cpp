// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: bytes -> the readers `vpfsim merge` and `--resume` trust (per-seed
// records, CSV lines, manifest JSON). They must reject, never crash or accept garbage.
#include <string>
#include <string_view>

#include "csv.hpp"
#include "json.hpp"
#include "records.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)vpfsim::parse_record(text);
  (void)vpfsim::split_csv_line(text);
  (void)vpfsim::json_parse(text);
  (void)vpfsim::json_parse(text, "seed_status");  // --resume and merge skip the per-seed entries
  return 0;
}
