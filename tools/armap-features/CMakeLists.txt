# armap-features: thin front end over armap_features / armap_features_eval (decoding through the drivers).
armap_tool(armap-features SOURCES main.cpp
           DEPS armap_features armap_features_eval armap_drivers_bundle_input armap_config armap_io)
