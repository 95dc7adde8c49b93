finemotion_add_test(verify_test
  SOURCES campaign_test.cc campaign_svg_test.cc random_stream_test.cc statistics_test.cc
          world_sampler_test.cc zone_map_campaign_test.cc
  DEPS finemotion::verify finemotion::planner finemotion::io tinyxml2::tinyxml2)
