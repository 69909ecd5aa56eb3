# install: see issue 5
