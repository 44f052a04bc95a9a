# campaign: a base scenario over a grid and random draws of its values (hil-campaign): the
# campaign file, its points and shards, the offline runs on every core, the subset on the bus
# (hil-run as a subprocess), the campaign folder's files and the merge of shards.
add_library(campaign STATIC
  campaign.cpp
  runner.cpp
  table.cpp)
target_include_directories(campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(campaign PUBLIC verdict sim Threads::Threads)
adrc_target_defaults(campaign)
