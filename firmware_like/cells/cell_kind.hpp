// The kinds of spatial cell the controller can label and learn, and how a boundary cell reads
// its distance from the scan. The numeric values of CellKind are the wire's CELLS_* constants
// (idl/Activations.idl), so a kind crosses the wire as its value.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace bcnav::fw::cells {

enum class CellKind : std::uint8_t { kB8 = 1, kB12 = 2, kB24 = 3, kG24 = 4, kHd12 = 5 };

inline constexpr int kHeadDirectionCells = 12;
inline constexpr int kGridCells = 24;
inline constexpr int kMaxCellCount = 24;  // the largest cell_count(), = hal::kMaxCells

// Cells of a kind: 8, 12, 24 (boundary), 24 (grid), 12 (head direction); 0 for a bad value.
int cell_count(CellKind kind);
// "b8", "b12", "b24", "g24", "hd12"; "?" for a value outside the enum.
const char* to_string(CellKind kind);
std::optional<CellKind> parse_cell_kind(std::string_view name);
bool is_boundary(CellKind kind);

// Which laser distance a boundary cell sees.
//   kRay:       the ray nearest in angle to the cell's direction (the paper: one ray per cell).
//   kSectorMin: the nearest obstacle over the rays in the cell's sector, so that a thin
//               obstacle between the cell directions still shows when the scan is denser than
//               the cells.
enum class RangeSampling : std::uint8_t { kRay = 0, kSectorMin = 1 };

const char* to_string(RangeSampling sampling);  // "ray", "sector-min"
std::optional<RangeSampling> parse_range_sampling(std::string_view name);

}  // namespace bcnav::fw::cells
