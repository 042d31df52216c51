# edgetrack::perception — placeholder target; its sources arrive with the perception
# issue (see ../shared/ARCHITECTURE.md). Links its dependencies already so
# consumers can depend on the target name now.
edgetrack_add_library(perception INTERFACE)
target_link_libraries(edgetrack_perception INTERFACE edgetrack::data)
