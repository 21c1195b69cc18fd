#include "firmware_like/cells/cell_kind.hpp"

namespace bcnav::fw::cells {

int cell_count(CellKind kind) {
  switch (kind) {
    case CellKind::kB8:
      return 8;
    case CellKind::kB12:
      return 12;
    case CellKind::kB24:
      return 24;
    case CellKind::kG24:
      return kGridCells;
    case CellKind::kHd12:
      return kHeadDirectionCells;
  }
  return 0;
}

const char* to_string(CellKind kind) {
  switch (kind) {
    case CellKind::kB8:
      return "b8";
    case CellKind::kB12:
      return "b12";
    case CellKind::kB24:
      return "b24";
    case CellKind::kG24:
      return "g24";
    case CellKind::kHd12:
      return "hd12";
  }
  return "?";
}

std::optional<CellKind> parse_cell_kind(std::string_view name) {
  for (CellKind k :
       {CellKind::kB8, CellKind::kB12, CellKind::kB24, CellKind::kG24, CellKind::kHd12}) {
    if (name == to_string(k)) {
      return k;
    }
  }
  return std::nullopt;
}

bool is_boundary(CellKind kind) {
  return kind == CellKind::kB8 || kind == CellKind::kB12 || kind == CellKind::kB24;
}

const char* to_string(RangeSampling sampling) {
  switch (sampling) {
    case RangeSampling::kRay:
      return "ray";
    case RangeSampling::kSectorMin:
      return "sector-min";
  }
  return "?";
}

std::optional<RangeSampling> parse_range_sampling(std::string_view name) {
  if (name == "ray") {
    return RangeSampling::kRay;
  }
  if (name == "sector-min") {
    return RangeSampling::kSectorMin;
  }
  return std::nullopt;
}

}  // namespace bcnav::fw::cells
