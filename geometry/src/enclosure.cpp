// Placeholder while issue 7 is in progress; replaced by the implementation.
#include "pgcd/geometry/enclosure.h"
