# mmmesh
