# phong_ui_base: what every ui/ target shares, header-only (ui::Outcome, errors as values).
# Qt Core and phong_io (core::Error) only, so ui/gl and ui/editing both use it and neither
# depends on the other.
add_library(phong_ui_base INTERFACE)
target_link_libraries(phong_ui_base INTERFACE Qt6::Core phong_io)
