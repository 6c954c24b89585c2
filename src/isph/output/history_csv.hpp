#pragma once
// The step history as CSV: one header line, then one row per StepRecord, flushed at once so that a run
// that fails or is killed still leaves a readable file.
#include <cstddef>
#include <filesystem>
#include <fstream>

#include "isph/output/records.hpp"

namespace isph {

class HistoryCsv {
 public:
  // Opens (truncates) path and writes the header for body_count bodies; std::runtime_error naming the path
  // if it cannot be opened.
  HistoryCsv(const std::filesystem::path& path, std::size_t body_count);

  // One row; record.bodies must hold exactly body_count bodies (std::invalid_argument otherwise).
  void write(const StepRecord& record);

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::size_t body_count_;
  std::ofstream out_;
};

}  // namespace isph
