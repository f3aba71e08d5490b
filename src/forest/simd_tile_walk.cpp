#include "forest/simd_tile_walk.hpp"

#include "core/x86_intrinsics.hpp"

namespace handseg::detail {

#ifdef HANDSEG_X86_SIMD
namespace {

// Trees walked at once over a tile: their steps do not depend on one another, so one tree's
// loads overlap the others'. Four: fewer leave loads waiting, more spill registers.
constexpr int kTreesInFlight = 4;

// The points of a tile at a node, waiting for the walk to come back to them.
struct Pending {
  std::uint32_t node;
  std::uint64_t points;
};

// One tree's walk, depth first: its pending nodes and the points that reached a leaf of class 1.
struct TreeWalk {
  const PackedNode* nodes;
  const std::uint8_t* leaf_class;
  std::uint64_t hand;
  int pending;
  Pending stack[kTileWalkMaxDepth + 2];  // one per level below the current node, and the one taken
};

// One step without a data-dependent branch (a branch on the points mispredicts often): takes a
// pending node; a split puts back each child some of its points reach (the right one first, so the
// left one comes next: preorder, neighbouring nodes), and a leaf adds its points to `hand` when its
// class is 1. A leaf tests feature 0 against -inf and names itself as its right child: `split` is 0
// and it puts nothing back.
template <class Isa>
inline void tile_step(TreeWalk& w, unsigned feature_bits, std::uint32_t feature_mask,
                      const float* tile) {
  const Pending item = w.stack[--w.pending];
  const PackedNode n = w.nodes[item.node];
  const std::uint32_t right = n.packed >> feature_bits;
  const std::uint64_t greater =
      Isa::greater(tile + (std::size_t{n.packed & feature_mask} << kTileWalkShift), n.threshold);
  const std::uint64_t go_right = item.points & greater, go_left = item.points & ~greater;
  w.hand |= item.points & (0 - static_cast<std::uint64_t>(w.leaf_class[item.node]));
  const int split = right != item.node;
  w.stack[w.pending] = {right, go_right};
  w.pending += split & (go_right != 0);
  w.stack[w.pending] = {item.node + 1, go_left};
  w.pending += split & (go_left != 0);
}

// Every tree over the tile, kTreesInFlight at once; a slot whose tree is done adds that tree's
// votes and takes the next tree. With early exit, a point leaves once settled after the trees
// done so far, counting those still in flight as not done (left to walk): with the exact rule,
// whatever they and the rest vote, its side stays.
template <class Isa>
inline TileWalkResult tile_walk(Isa& isa, const PackedNode* nodes, const std::uint8_t* leaf_class,
                                const TreeSpan* spans, std::size_t trees, std::size_t later_trees,
                                unsigned feature_bits, const float* tile, std::uint64_t points,
                                const EarlyExit* exit) {
  const std::uint32_t feature_mask = (1u << feature_bits) - 1u;
  TreeWalk walks[kTreesInFlight];
  std::size_t next = 0, done = 0;
  auto start = [&](TreeWalk& w) {
    w.pending = 0;
    if (next >= trees || points == 0) return 0;
    w.nodes = nodes + spans[next].first;
    w.leaf_class = leaf_class + spans[next].first;
    w.hand = 0;
    w.stack[0] = {0, points};
    w.pending = 1;
    ++next;
    return 1;
  };
  int running = 0;
  std::size_t visits = 0;
  std::uint64_t inside = 0, outside = 0;
  for (TreeWalk& w : walks) running += start(w);
  while (running > 0) {
    for (TreeWalk& w : walks) {
      if (w.pending == 0) continue;
      tile_step<Isa>(w, feature_bits, feature_mask, tile);
      ++visits;
      if (w.pending != 0) continue;
      isa.add(w.hand);
      ++done;
      if (exit) {
        const int left = static_cast<int>(trees - done + later_trees);
        const std::uint64_t yes = isa.at_least(exit->yes_at(left)) & points;
        const std::uint64_t no = isa.at_most(exit->no_at(left)) & points;
        inside |= yes;
        outside |= no;
        points &= ~(yes | no);
      }
      running -= 1 - start(w);
    }
  }
  return {points, visits, inside, outside};
}

// Votes of the 64 points in one register; AVX512BW adds under a 64-bit mask.
struct Avx512 {
  __m512i votes;

  __attribute__((target("avx512f,avx512bw"))) static std::uint64_t greater(const float* column,
                                                                           float threshold) {
    const __m512 t = _mm512_set1_ps(threshold);
    const __mmask16 a = _mm512_cmp_ps_mask(_mm512_loadu_ps(column), t, _CMP_GT_OQ);
    const __mmask16 b = _mm512_cmp_ps_mask(_mm512_loadu_ps(column + 16), t, _CMP_GT_OQ);
    const __mmask16 c = _mm512_cmp_ps_mask(_mm512_loadu_ps(column + 32), t, _CMP_GT_OQ);
    const __mmask16 d = _mm512_cmp_ps_mask(_mm512_loadu_ps(column + 48), t, _CMP_GT_OQ);
    return _mm512_kunpackd(_mm512_kunpackw(d, c), _mm512_kunpackw(b, a));
  }
  __attribute__((target("avx512f,avx512bw"))) void add(std::uint64_t hand) {
    votes = _mm512_mask_add_epi8(votes, hand, votes, _mm512_set1_epi8(1));
  }
  // The points of at least (at most) `votes_wanted` votes; EarlyExit's bounds lie in [-1, 256].
  __attribute__((target("avx512f,avx512bw"))) std::uint64_t at_least(int votes_wanted) const {
    if (votes_wanted <= 0) return ~std::uint64_t{0};
    if (votes_wanted > 255) return 0;
    return _mm512_cmpge_epu8_mask(votes, _mm512_set1_epi8(static_cast<char>(votes_wanted)));
  }
  __attribute__((target("avx512f,avx512bw"))) std::uint64_t at_most(int votes_wanted) const {
    if (votes_wanted < 0) return 0;
    if (votes_wanted >= 255) return ~std::uint64_t{0};
    return _mm512_cmple_epu8_mask(votes, _mm512_set1_epi8(static_cast<char>(votes_wanted)));
  }
};

// Votes in two registers of 32; a mask's bits become bytes by a shuffle and a compare.
struct Avx2 {
  __m256i low, high;

  __attribute__((target("avx2"))) static std::uint64_t greater(const float* column,
                                                               float threshold) {
    const __m256 t = _mm256_set1_ps(threshold);
    std::uint64_t out = 0;
    for (int j = 0; j < 8; ++j)
      out |= static_cast<std::uint64_t>(static_cast<unsigned>(
                 _mm256_movemask_ps(_mm256_cmp_ps(_mm256_loadu_ps(column + 8 * j), t, _CMP_GT_OQ))))
             << (8 * j);
    return out;
  }
  // 0xff at byte i where bit i of the 32 is set.
  __attribute__((target("avx2"))) static __m256i bytes_of(std::uint32_t bits) {
    const __m256i spread =
        _mm256_shuffle_epi8(_mm256_set1_epi32(static_cast<int>(bits)),
                            _mm256_setr_epi8(0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2,
                                             2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3));
    const __m256i bit = _mm256_set1_epi64x(static_cast<long long>(0x8040201008040201ull));
    return _mm256_cmpeq_epi8(_mm256_and_si256(spread, bit), bit);
  }
  __attribute__((target("avx2"))) void add(std::uint64_t hand) {
    low = _mm256_sub_epi8(low, bytes_of(static_cast<std::uint32_t>(hand)));  // minus -1 adds 1
    high = _mm256_sub_epi8(high, bytes_of(static_cast<std::uint32_t>(hand >> 32)));
  }
  // As Avx512's, by unsigned max and min (AVX2 has no unsigned byte compare).
  __attribute__((target("avx2"))) static std::uint64_t mask_of(__m256i low_bytes,
                                                               __m256i high_bytes) {
    return static_cast<std::uint32_t>(_mm256_movemask_epi8(low_bytes)) |
           static_cast<std::uint64_t>(static_cast<std::uint32_t>(_mm256_movemask_epi8(high_bytes)))
               << 32;
  }
  __attribute__((target("avx2"))) std::uint64_t at_least(int votes_wanted) const {
    if (votes_wanted <= 0) return ~std::uint64_t{0};
    if (votes_wanted > 255) return 0;
    const __m256i w = _mm256_set1_epi8(static_cast<char>(votes_wanted));
    return mask_of(_mm256_cmpeq_epi8(_mm256_max_epu8(low, w), low),
                   _mm256_cmpeq_epi8(_mm256_max_epu8(high, w), high));
  }
  __attribute__((target("avx2"))) std::uint64_t at_most(int votes_wanted) const {
    if (votes_wanted < 0) return 0;
    if (votes_wanted >= 255) return ~std::uint64_t{0};
    const __m256i w = _mm256_set1_epi8(static_cast<char>(votes_wanted));
    return mask_of(_mm256_cmpeq_epi8(_mm256_min_epu8(low, w), low),
                   _mm256_cmpeq_epi8(_mm256_min_epu8(high, w), high));
  }
};

// flatten: the generic walk and its steps are inlined here, where the target allows the kernel's
// instructions (a template cannot carry a target of its own).
__attribute__((target("avx512f,avx512bw"), flatten)) TileWalkResult tile_walk_avx512(
    const PackedNode* nodes, const std::uint8_t* leaf_class, const TreeSpan* spans,
    std::size_t trees, std::size_t later_trees, unsigned feature_bits, const float* tile,
    std::uint64_t points, const EarlyExit* exit, std::uint8_t* votes) {
  Avx512 isa{_mm512_loadu_si512(votes)};
  const TileWalkResult r = tile_walk(isa, nodes, leaf_class, spans, trees, later_trees,
                                     feature_bits, tile, points, exit);
  _mm512_storeu_si512(votes, isa.votes);
  return r;
}

__attribute__((target("avx2"), flatten)) TileWalkResult tile_walk_avx2(
    const PackedNode* nodes, const std::uint8_t* leaf_class, const TreeSpan* spans,
    std::size_t trees, std::size_t later_trees, unsigned feature_bits, const float* tile,
    std::uint64_t points, const EarlyExit* exit, std::uint8_t* votes) {
  Avx2 isa{_mm256_loadu_si256(reinterpret_cast<const __m256i*>(votes)),
           _mm256_loadu_si256(reinterpret_cast<const __m256i*>(votes + 32))};
  const TileWalkResult r = tile_walk(isa, nodes, leaf_class, spans, trees, later_trees,
                                     feature_bits, tile, points, exit);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(votes), isa.low);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(votes + 32), isa.high);
  return r;
}

}  // namespace

TileWalkResult simd_tile_walk(SimdLevel kernel, const PackedNode* nodes,
                              const std::uint8_t* leaf_class, const TreeSpan* spans,
                              std::size_t trees, std::size_t later_trees, unsigned feature_bits,
                              const float* tile, std::uint64_t points, const EarlyExit* exit,
                              std::uint8_t votes[kTileWalkPoints]) {
  if (kernel == SimdLevel::Avx512)
    return tile_walk_avx512(nodes, leaf_class, spans, trees, later_trees, feature_bits, tile,
                            points, exit, votes);
  if (kernel == SimdLevel::Avx2)
    return tile_walk_avx2(nodes, leaf_class, spans, trees, later_trees, feature_bits, tile, points,
                          exit, votes);
  return {points, 0, 0, 0};
}

#else

TileWalkResult simd_tile_walk(SimdLevel, const PackedNode*, const std::uint8_t*, const TreeSpan*,
                              std::size_t, std::size_t, unsigned, const float*,
                              std::uint64_t points, const EarlyExit*,
                              std::uint8_t[kTileWalkPoints]) {
  return {points, 0, 0, 0};
}

#endif

}  // namespace handseg::detail
