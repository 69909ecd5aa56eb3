#pragma once
// Validation scans over large arrays (importers, ModelAsset::validate): whole
// blocks are reduced without a branch per value, so the compiler vectorises them,
// and only a block that fails is searched for its first bad value.
#include <cstddef>
#include <cstdint>

namespace ossa {

/// Index of the first NaN or infinity among `n` floats, or `n` when all are finite.
std::size_t firstNonFinite(const float* values, std::size_t n) noexcept;

/// Index of the first value that is not greater than the one before it (a NaN
/// counts as not greater), or `n` when the `n` floats strictly increase.
std::size_t firstNotIncreasing(const float* values, std::size_t n) noexcept;

/// Index of the first value that is `limit` or more, or `n` when all are below it.
std::size_t firstNotBelow(const std::uint32_t* values, std::size_t n, std::uint32_t limit) noexcept;

}  // namespace ossa
