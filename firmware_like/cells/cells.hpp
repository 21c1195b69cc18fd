// The spatial cells in one include: kinds, the scan view, boundary, head direction and grid
// cells, and the per-tick label.
#pragma once

#include "cells/boundary.hpp"   // IWYU pragma: export
#include "cells/cell_kind.hpp"  // IWYU pragma: export
#include "cells/labels.hpp"     // IWYU pragma: export
#include "cells/place.hpp"      // IWYU pragma: export
#include "cells/scan_view.hpp"  // IWYU pragma: export
