#include "prospec/core/csv_rows.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace prospec::core {

int64_t keep_csv_rows(const std::filesystem::path& path, int column,
                      const std::function<bool(int64_t)>& keep) {
  std::ifstream in(path);
  if (!in) return 0;
  int64_t count = 0;
  std::string line, kept;
  for (bool header = true; std::getline(in, line); header = false) {
    std::stringstream fields(line);
    std::string field;
    for (int i = 0; i <= column && std::getline(fields, field, ','); ++i) {
    }
    if (header || keep(std::strtoll(field.c_str(), nullptr, 10))) {
      kept += line + '\n';
      count += header ? 0 : 1;
    }
  }
  in.close();
  std::ofstream(path, std::ios::trunc) << kept;
  return count;
}

}  // namespace prospec::core
