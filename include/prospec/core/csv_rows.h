// Rows of a run's CSV files (train.csv, eval.csv) after a resume: the rows written after the
// checkpoint go, so that the resumed run appends where the checkpoint left off. No torch.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>

namespace prospec::core {

// Keeps the header and the rows whose integer in `column` (0-based; env steps) passes `keep`,
// rewriting `path` in place. Returns the number of data rows kept (0 when there is no file).
int64_t keep_csv_rows(const std::filesystem::path& path, int column,
                      const std::function<bool(int64_t)>& keep);

}  // namespace prospec::core
