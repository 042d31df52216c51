# edgetrack::fusion — placeholder target; its sources arrive with the perception
# issue (see ../shared/ARCHITECTURE.md). Links its dependencies already so
# consumers can depend on the target name now.
edgetrack_add_library(fusion INTERFACE)
target_link_libraries(edgetrack_fusion INTERFACE edgetrack::data)
