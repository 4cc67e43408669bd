# Tools that are neither peer nor shared library: the pass-through emulator (skytrack-link, link/)
# and the tracker evaluation (skytrack-eval, eval/). The scripts beside them set up and test the project.
add_subdirectory(link)
add_subdirectory(eval)
