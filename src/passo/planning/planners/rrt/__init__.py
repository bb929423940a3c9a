"""The RRT family: RRT, RRTConnect, pRRT, LazyRRT, RRT*."""
