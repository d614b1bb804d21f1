#include <vector>

#include <gtest/gtest.h>

#include "parallel.hpp"

using mathchan::cli::reader_threads;

TEST(ReaderThreads, OneLogGetsEveryJobAndABatchOneThreadPerLog) {
  EXPECT_EQ(reader_threads(2, 1), 2u);  // one log, both cores
  EXPECT_EQ(reader_threads(2, 8), 1u);  // two logs at once, one thread each
  EXPECT_EQ(reader_threads(1, 8), 1u);  // --jobs 1: one thread in all
  EXPECT_EQ(reader_threads(1, 1), 1u);
  EXPECT_EQ(reader_threads(8, 3), 2u);  // three logs at once share eight threads
  EXPECT_EQ(reader_threads(4, 0), 4u);  // an empty batch asks for nothing odd
}

TEST(ForEachIndex, EveryIndexOnceOnAnyNumberOfThreads) {
  for (unsigned jobs : {1u, 2u, 5u}) {
    std::vector<int> seen(13, 0);
    mathchan::cli::for_each_index(seen.size(), jobs, [&](std::size_t i) { ++seen[i]; });
    EXPECT_EQ(seen, std::vector<int>(13, 1)) << jobs;
  }
}
