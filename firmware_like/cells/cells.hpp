// The spatial cells in one include: kinds, the scan view, boundary, head direction and grid
// cells, and the per-tick label.
#pragma once

#include "firmware_like/cells/boundary.hpp"   // IWYU pragma: export
#include "firmware_like/cells/cell_kind.hpp"  // IWYU pragma: export
#include "firmware_like/cells/labels.hpp"     // IWYU pragma: export
#include "firmware_like/cells/place.hpp"      // IWYU pragma: export
#include "firmware_like/cells/scan_view.hpp"  // IWYU pragma: export
