#include "mathchan/dataset.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::Dataset;
using mathchan::FileMetadata;
using mathchan::GraphError;
using mathchan::TimeBase;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

namespace {
mathchan::ChannelPtr make(const std::string& name) {
  ChannelInfo i;
  i.name = name;
  return Channel::create(i, TimeBase::uniform(1, 1.0), {0.0});
}
Dataset sample() {
  FileMetadata meta;
  meta.source_path = "run.vbo";
  Dataset d(meta);
  d.add(make("velocity"));
  d.add(make("heading"));
  d.add(make("YawRate"));
  return d;
}
}  // namespace

TEST(Dataset, KeepsFileOrder) {
  EXPECT_THAT(sample().names(), ElementsAre("velocity", "heading", "YawRate"));
}

TEST(Dataset, RejectsDuplicateName) {
  Dataset d = sample();
  try {
    d.add(make("heading"));
    FAIL() << "expected an error";
  } catch (const GraphError& e) {
    EXPECT_THAT(e.what(), HasSubstr("channel 'heading' is already defined in 'run.vbo'"));
  }
}

TEST(Dataset, UnknownChannelSuggestsNearestNames) {
  const Dataset d = sample();
  try {
    (void)d.at("heading_");
    FAIL() << "expected an error";
  } catch (const GraphError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown channel 'heading_' in 'run.vbo' (did you mean "
                                    "'heading'?)"));
  }
}

TEST(Dataset, FindReturnsNullForUnknown) {
  EXPECT_EQ(sample().find("nope"), nullptr);
  EXPECT_NE(sample().find("YawRate"), nullptr);
}

TEST(Dataset, PutReplacesInPlace) {
  Dataset d = sample();
  d.put(make("heading"));
  d.put(make("radius"));
  EXPECT_THAT(d.names(), ElementsAre("velocity", "heading", "YawRate", "radius"));
}
