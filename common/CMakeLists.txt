# common: what every layer shares and nothing else: the configuration error type (one type, one
# format) and the text of a system error. Standard C++ only.
add_library(adrc_common STATIC config_error.cpp errno_text.cpp)
target_include_directories(adrc_common PUBLIC ${PROJECT_SOURCE_DIR})
adrc_target_defaults(adrc_common)
