#include "BubbleSolver.h"
