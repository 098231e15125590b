// Deferred<T>: built only by emplace(), destroyed exactly once.
#include "strata/core/deferred.h"

#include <gtest/gtest.h>

namespace strata {
namespace {

struct Counted {
  static inline int alive = 0;
  int value;
  explicit Counted(int v) : value(v) { ++alive; }
  Counted(const Counted&) = delete;
  ~Counted() { --alive; }
};

TEST(Deferred, StaysEmptyUntilEmplacedAndDestroysWhatItBuilt) {
  Counted::alive = 0;
  {
    Deferred<Counted> d;
    EXPECT_FALSE(d);
    EXPECT_EQ(Counted::alive, 0);
    Counted& c = d.emplace(7);
    EXPECT_TRUE(d);
    EXPECT_EQ(&c, &*d);
    EXPECT_EQ(d->value, 7);
    EXPECT_EQ(Counted::alive, 1);
    d.emplace(9);  // replaces: the first one is destroyed
    EXPECT_EQ(d->value, 9);
    EXPECT_EQ(Counted::alive, 1);
  }
  EXPECT_EQ(Counted::alive, 0);
}

TEST(Deferred, ResetDestroysOnce) {
  Counted::alive = 0;
  {
    Deferred<Counted> d;
    d.emplace(1);
    d.reset();
    EXPECT_FALSE(d);
    EXPECT_EQ(Counted::alive, 0);
    d.reset();
  }
  EXPECT_EQ(Counted::alive, 0);
}

}  // namespace
}  // namespace strata
