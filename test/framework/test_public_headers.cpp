// The framework's public headers, all in one translation unit, before anything else: each
// compiles on its own terms, and none pulls in tinyxml2, which the framework uses inside only
// (an installed framework's users need not have its headers).
#include "star/Activity.hpp"
#include "star/Clock.hpp"
#include "star/Component.hpp"
#include "star/Config.hpp"
#include "star/Deployment.hpp"
#include "star/Functionality.hpp"
#include "star/Logging.hpp"
#include "star/Plugin.hpp"
#include "star/PluginSetup.hpp"
#include "star/Property.hpp"
#include "star/Runtime.hpp"
#include "star/Status.hpp"
#include "star/Topic.hpp"
#include "star/TopicTypeName.hpp"

#ifdef TINYXML2_INCLUDED
#error "a public framework header includes tinyxml2"
#endif

#include <gtest/gtest.h>

namespace {

struct Unnamed {};

TEST(PublicHeaders, ATypeWithoutATopicTypeNameIsNamedAsWrittenInCpp) {
  EXPECT_EQ(star::TopicTypeName<double>::get(), "double");
  EXPECT_EQ(star::TopicTypeName<std::vector<int>>::get(), "std::vector<int, std::allocator<int> >");
  EXPECT_EQ(star::TopicTypeName<Unnamed>::get(), "(anonymous namespace)::Unnamed");
}

}  // namespace
