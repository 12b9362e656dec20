// The peer: Boost.Geometry's R-tree, packed by its range constructor, with
// the two closest-hit queries a C++ programmer would write: the `path`
// predicate (its k values nearest to the segment's start along it, k = 1)
// and `intersects` followed by a minimum.
//
// `bgi::path` is experimental in Boost 1.74: only declared when
// BOOST_GEOMETRY_INDEX_DETAIL_EXPERIMENTAL is defined. That macro also makes
// rtree.hpp include detail/serialization.hpp, which does not compile with
// g++ 12 (it names Boost.Serialization functions it never includes and
// templates with the wrong arity). The path query needs nothing from it, so
// this header marks it as already included (its include guard) and declares
// the two view templates that rtree.hpp befriends from it. Nothing else of
// Boost is changed or copied. Include this header before any other Boost
// header, and only here.
#pragma once

#ifdef SCENETREE_BENCH_HAS_BOOST

#define BOOST_GEOMETRY_INDEX_DETAIL_EXPERIMENTAL
#define BOOST_GEOMETRY_INDEX_DETAIL_SERIALIZATION_HPP  // skipped: see above
namespace boost::geometry::index::detail::rtree {
template <typename Rtree>
class private_view;
template <typename Rtree>
class const_private_view;
}  // namespace boost::geometry::index::detail::rtree

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#endif  // SCENETREE_BENCH_HAS_BOOST
