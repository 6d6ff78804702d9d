# The DDS contract: IDL types compiled with idlc, wrapped once in a static library, plus the
# topic names, QoS and a move-only participant shared by the server bridge and the client.
find_package(CycloneDDS REQUIRED)

idlc_generate(TARGET corniche_proto_idl FILES corniche.idl ros2_joint_state.idl)

add_library(corniche_proto STATIC dds.cpp)
corniche_target_defaults(corniche_proto)
# idlc_generate gives an INTERFACE target that would attach the generated .c files to every
# consumer: link it PRIVATE so they are compiled here only, and export the header folder.
target_link_libraries(corniche_proto PRIVATE corniche_proto_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(corniche_proto PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
