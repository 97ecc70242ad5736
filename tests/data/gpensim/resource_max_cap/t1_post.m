function [transition] = t1_post(transition)
release();
