layout: classical
