/**
 * @file SurfaceParallel.h
 * @brief The 3D solver's deterministic parallel loops (private to
 * SurfaceSolver.cxx and SurfaceSolverFilm.cxx): an OpenMP loop over items
 * and sums in fixed blocks, so that results are bit for bit the same with
 * any thread count.
 */
#ifndef bubbleflow_SurfaceParallel_h
#define bubbleflow_SurfaceParallel_h

#include <array>
#include <cstddef>

namespace bubbleflow
{
namespace surface_detail
{

/// Fixed blocks of the parallel sums, whatever the thread count, so that the
/// result is bit for bit the same with 1 or 2 threads.
constexpr std::size_t SumBlocks = 64;

template <class F>
void ParallelFor(std::size_t n, int threads, F&& f)
{
  const long long count = static_cast<long long>(n);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long i = 0; i < count; ++i)
  {
    f(static_cast<std::size_t>(i));
  }
}

/// Deterministic parallel sums of K values: f(i, acc) adds vertex i's terms.
template <int K, class F>
std::array<double, K> ParallelSums(std::size_t n, int threads, F&& f)
{
  std::array<std::array<double, K>, SumBlocks> partial{};
  const long long blocks = static_cast<long long>(SumBlocks);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long b = 0; b < blocks; ++b)
  {
    std::array<double, K> acc{};
    const std::size_t lo = n * static_cast<std::size_t>(b) / SumBlocks;
    const std::size_t hi = n * static_cast<std::size_t>(b + 1) / SumBlocks;
    for (std::size_t i = lo; i < hi; ++i)
    {
      f(i, acc);
    }
    partial[static_cast<std::size_t>(b)] = acc;
  }
  std::array<double, K> total{};
  for (const auto& p : partial)
  {
    for (int k = 0; k < K; ++k)
    {
      total[k] += p[k];
    }
  }
  return total;
}

} // namespace surface_detail
} // namespace bubbleflow

#endif
