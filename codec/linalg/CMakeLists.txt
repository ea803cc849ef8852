# Dense linear algebra two stages share (STYLE.md "The house": what two
# stages share goes down the tree): the PCA of the `pca` residual coder and
# the `kg-pca` baseline. Depends on core only.
famc_add_library(famc_linalg famc_core Eigen3::Eigen)
