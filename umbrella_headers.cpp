#include <handseg/segment.hpp>
