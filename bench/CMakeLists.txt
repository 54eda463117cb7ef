# benchmarks are added by the modules
