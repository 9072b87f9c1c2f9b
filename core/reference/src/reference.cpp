#include "furrow/reference/reference.hpp"
