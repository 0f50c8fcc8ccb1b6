// Text helpers: the comma-list splitter the command-line tools and benchmarks share.
#include "frontend/text_util.h"

#include <catch2/catch.hpp>

using namespace polyc::frontend;
using Items = std::vector<std::string>;

TEST_CASE("split_list: items in order, empty items dropped, no trimming", "[text]") {
  CHECK(split_list("x,y,dx,dy") == Items{"x", "y", "dx", "dy"});
  CHECK(split_list("ghost_2_5") == Items{"ghost_2_5"});
  CHECK(split_list("").empty());
  CHECK(split_list(",,,").empty());
  CHECK(split_list(",3,,5,") == Items{"3", "5"});
  CHECK(split_list(" a , b") == Items{" a ", " b"});
}

TEST_CASE("split_list: another separator", "[text]") {
  CHECK(split_list("lsq;minimax;;", ';') == Items{"lsq", "minimax"});
  CHECK(split_list("a,b;c", ';') == Items{"a,b", "c"});
}
