# Readers and writers, one file pair per format; the scene formats go through
# Debian's tinygltf (libtinygltf-dev) and assimp (libassimp-dev).
famc_add_library(famc_io famc_mesh OpenMP::OpenMP_CXX TinyGLTF::TinyGLTF assimp::assimp)
target_compile_definitions(famc_io PRIVATE FAMC_TINYGLTF_VERSION="${TinyGLTF_VERSION}")
