// The table of render modes (sgRayCaster.h): every name maps to its mode and back, and an unknown
// name is refused with a message that lists every mode.
#include "sgRayCaster.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

using namespace sparsegrid;

TEST(RenderModes, EveryNameRoundTripsThroughTheTable)
{
  std::set<std::string> names, labels;
  for (std::size_t i = 0; i < RenderModeTable.size(); ++i)
  {
    const RenderModeEntry& entry = RenderModeTable[i];
    EXPECT_EQ(static_cast<std::size_t>(entry.Mode), i) << entry.Name;
    EXPECT_EQ(RenderModeFromName(entry.Name), entry.Mode) << entry.Name;
    EXPECT_EQ(std::string(RenderModeName(entry.Mode)), entry.Name);
    EXPECT_FALSE(std::string(entry.Name).empty());
    EXPECT_FALSE(std::string(entry.Label).empty());
    names.insert(entry.Name);
    labels.insert(entry.Label);
  }
  EXPECT_EQ(names.size(), RenderModeTable.size()) << "names must differ";
  EXPECT_EQ(labels.size(), RenderModeTable.size()) << "labels must differ";
  EXPECT_EQ(RenderModeTable.back().Mode, RenderMode::Slice); // the enum's last
}

TEST(RenderModes, AnUnknownNameIsRefusedListingEveryMode)
{
  for (const std::string bad : { "", "DVR", "volume", "dvr " })
  {
    try
    {
      RenderModeFromName(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    }
    catch (const std::invalid_argument& error)
    {
      const std::string message = error.what();
      EXPECT_NE(message.find("'" + bad + "'"), std::string::npos) << message;
      EXPECT_NE(message.find(RenderModeChoices()), std::string::npos) << message;
      for (const RenderModeEntry& entry : RenderModeTable)
        EXPECT_NE(message.find(entry.Name), std::string::npos) << entry.Name << ": " << message;
    }
  }
  // As a sentence lists them: "a, b, ... or z".
  const std::string choices = RenderModeChoices();
  EXPECT_EQ(choices.rfind(std::string(" or ") + RenderModeTable.back().Name),
    choices.size() - 4 - std::string(RenderModeTable.back().Name).size())
    << choices;
  EXPECT_EQ(choices.find(RenderModeTable.front().Name), 0u) << choices;
}

TEST(RenderModes, AValueOutsideTheEnumHasNoName)
{
  EXPECT_THROW(
    RenderModeName(static_cast<RenderMode>(RenderModeTable.size())), std::invalid_argument);
  EXPECT_THROW(RenderModeName(static_cast<RenderMode>(-1)), std::invalid_argument);
}
