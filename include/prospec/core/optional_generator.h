// An optional random generator argument, as libtorch's own functions take it. libtorch 1.13
// (Debian 12) has its own c10::optional; from PyTorch 2.2 on that is an alias of std::optional,
// which later releases deprecate (and warn about): use whichever this libtorch means.
#pragma once

#include <ATen/core/Generator.h>
#include <torch/version.h>

#if TORCH_VERSION_MAJOR > 2 || (TORCH_VERSION_MAJOR == 2 && TORCH_VERSION_MINOR >= 2)
#include <optional>
#else
#include <c10/util/Optional.h>
#endif

namespace prospec::core {

#if TORCH_VERSION_MAJOR > 2 || (TORCH_VERSION_MAJOR == 2 && TORCH_VERSION_MINOR >= 2)
using OptionalGenerator = std::optional<at::Generator>;
inline constexpr std::nullopt_t kNoGenerator = std::nullopt;
#else
using OptionalGenerator = c10::optional<at::Generator>;
inline constexpr c10::nullopt_t kNoGenerator = c10::nullopt;
#endif

}  // namespace prospec::core
