#include "dor/ui/QtProgress.hpp"
