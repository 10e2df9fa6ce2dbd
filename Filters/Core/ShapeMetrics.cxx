#include "ShapeMetrics.h"
