#include "TargetImageDecoder.h"
