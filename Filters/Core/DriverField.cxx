#include "DriverField.h"
