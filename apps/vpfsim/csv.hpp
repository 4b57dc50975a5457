// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// vpfsim's names for the project's one CSV reader and writer, <vpf/sim/csv.hpp> (the renderer
/// reads what vpfsim writes through the same code): locale-independent numbers that round-trip
/// exactly, RFC 4180 quoting, strict line and field splitting.

#include <vpf/sim/csv.hpp>

namespace vpfsim {

using vpf::sim::csv::csv_field;
using vpf::sim::csv::CsvRow;
using vpf::sim::csv::format_double;
using vpf::sim::csv::format_int;
using vpf::sim::csv::parse_double;
using vpf::sim::csv::parse_int;
using vpf::sim::csv::parse_u64;
using vpf::sim::csv::split_csv_line;
using vpf::sim::csv::split_lines;

}  // namespace vpfsim
