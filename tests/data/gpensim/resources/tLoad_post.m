function [] = tLoad_post(transition)
release();
