// FeatureMatrix's storage: large matrices on huge pages (core/huge_page_allocator.hpp).

#include "handseg/forest/feature_matrix.hpp"

#include "core/huge_page_allocator.hpp"

namespace handseg {

FeatureMatrix::FeatureMatrix(std::size_t r, std::size_t c) : rows(r), cols(c) {
  if (c != 0 && r > values.max_size() / c)
    detail::fail("a feature matrix of ", r, " x ", c, " values is too large");
  // Reserved, advised, then zeroed: the advice must come before the pages are first touched.
  values.reserve(r * c);
  if (r * c * sizeof(float) >= detail::HugePageAllocator<float>::kHugePage)
    detail::advise_huge_pages(values.data(), r * c * sizeof(float));
  values.resize(r * c);
}

}  // namespace handseg
